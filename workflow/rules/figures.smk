# One rule per thesis figure (filled in as the figure modules land).


def figure_outputs():
    """PDF of every figure the workflow draws."""
    return []
