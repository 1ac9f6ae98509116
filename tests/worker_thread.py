"""A module that starts a thread when imported: the worker must not fork after preloading it."""

import threading
import time

threading.Thread(target=time.sleep, args=(600,), daemon=True).start()
