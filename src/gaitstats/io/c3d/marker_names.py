"""Marker names of other labs mapped to the roles gaitstats uses (heel, toe, pelvis, knee, ankle).

Capture systems and marker sets name the same anatomical landmark differently: the heel is
``LHEE`` in Plug-in Gait, ``L.Heel`` in Cortex's Helen Hayes set, ``L_FCC`` in Qualisys's
IOR/CAST set and ``l heel`` in BTS's Davis protocol.  The science of gaitstats asks for a
landmark by its *role* (:data:`ROLES`); this module finds each role's label in a file, from
a built-in preset (:data:`PRESETS`, detected automatically) and an explicit map (config
``markers.map``, subject.yaml ``settings.markers.map``), and gives the trial's markers
under one canonical label per role (:data:`CANONICAL_LABELS`, the Plug-in Gait names the
rest of the package reads).

Labels are compared after :func:`normalized_label`: upper case, subject prefix
(``Test:``) removed, and spaces, dots, underscores and hyphens dropped, so ``r heel``,
``R_HEEL`` and ``R.Heel`` are one label.
"""

from __future__ import annotations

import re
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

__all__ = [
    "CANONICAL_LABELS",
    "PRESETS",
    "ROLES",
    "MarkerMap",
    "canonical_markers",
    "find_marker_map",
    "normalized_label",
]

#: Landmark roles on each side (``left_<role>`` / ``right_<role>``), and the pelvis's ``sacrum``.
SIDED_ROLES = ("heel", "toe", "first_metatarsal", "fifth_metatarsal", "asis", "psis", "greater_trochanter",
               "lateral_knee", "lateral_malleolus")
#: Every role a map may name: ``left_heel`` ... ``right_lateral_malleolus`` and ``sacrum``.
ROLES = tuple(f"{side}_{role}" for side in ("left", "right") for role in SIDED_ROLES) + ("sacrum",)
_TAIL = {"heel": "HEE", "toe": "TOE", "first_metatarsal": "MT1", "fifth_metatarsal": "MT5", "asis": "ASI",
         "psis": "PSI", "greater_trochanter": "GTR", "lateral_knee": "KNE", "lateral_malleolus": "ANK"}
#: Role -> the label the rest of gaitstats reads it by (Plug-in Gait's, with ``MT1``/``MT5`` for the
#: metatarsal heads, as :data:`gaitstats.signals.foot_placement.FOOT_MARKER_NAMES`, and ``GTR`` for the
#: greater trochanter, which Plug-in Gait does not place).
CANONICAL_LABELS = {**{f"{side}_{role}": side[0].upper() + tail for side in ("left", "right")
                       for role, tail in _TAIL.items()}, "sacrum": "SACR"}

#: Built-in presets: role -> candidate labels (normalised, :func:`normalized_label`); ``{S}`` is the
#: side letter (L or R).  Sources: Vicon's Plug-in Gait reference guide (Helen Hayes / Davis marker
#: set: LHEE, LTOE, LASI, LPSI, SACR, LKNE, LANK); Motion Analysis Cortex's Helen Hayes set (R.ASIS,
#: V.Sacral / VSAC, R.Knee, R.Ankle, R.Heel, R.Toe / R.TO); Qualisys's IOR/CAST gait set (L_IAS,
#: L_IPS, L_FLE, L_FAL, L_FCC, L_FM1, L_FM2, L_FM5; Cappozzo et al. 1995, Leardini et al. 2007); BTS's
#: Davis protocol (r asis, sacrum, r knee 1, r mall, r heel, r met; Davis et al. 1991).
PRESETS: dict[str, dict[str, tuple[str, ...]]] = {
    "plug_in_gait": {"heel": ("{S}HEE",), "toe": ("{S}TOE",), "first_metatarsal": ("{S}MT1",),
                     "fifth_metatarsal": ("{S}MT5",), "asis": ("{S}ASI",), "psis": ("{S}PSI",),
                     "greater_trochanter": ("{S}GTR", "{S}TRO"), "lateral_knee": ("{S}KNE",),
                     "lateral_malleolus": ("{S}ANK",), "sacrum": ("SACR",)},
    "cortex": {"heel": ("{S}HEEL", "{S}HEE"), "toe": ("{S}TOE", "{S}TO"), "fifth_metatarsal": ("{S}MT5",),
               "asis": ("{S}ASIS", "{S}ASI"), "psis": ("{S}PSIS", "{S}PSI"), "lateral_knee": ("{S}KNEE", "{S}KNE"),
               "lateral_malleolus": ("{S}ANKLE", "{S}ANK"), "sacrum": ("VSACRAL", "VSAC", "SACRAL", "SACR")},
    "qualisys": {"heel": ("{S}FCC",), "toe": ("{S}FM2", "{S}FM1"), "first_metatarsal": ("{S}FM1",),
                 "fifth_metatarsal": ("{S}FM5",), "asis": ("{S}IAS",), "psis": ("{S}IPS",),
                 "greater_trochanter": ("{S}FTC",), "lateral_knee": ("{S}FLE",), "lateral_malleolus": ("{S}FAL",), "sacrum": ("SACR", "SACRUM")},
    "bts": {"heel": ("{S}HEEL",), "toe": ("{S}MET", "{S}MT5", "{S}TOE"), "first_metatarsal": ("{S}MT1",),
            "fifth_metatarsal": ("{S}MET", "{S}MT5"), "asis": ("{S}ASIS",), "psis": ("{S}PSIS",),
            "greater_trochanter": ("{S}TROCH", "{S}GT"),
            "lateral_knee": ("{S}KNEE1", "{S}KNEELAT", "{S}KNEE"),
            "lateral_malleolus": ("{S}MALL", "{S}ANKLELAT", "{S}ANKLE"), "sacrum": ("SACRUM", "SACR")},
}
_SEPARATORS = re.compile(r"[\s._\-]+")


def normalized_label(label: str) -> str:
    """A label as presets and maps compare it: upper case, no subject prefix, no separators.

    Examples
    --------
    >>> [normalized_label(x) for x in ("r heel", "L_FCC", "R.TO", "Test:LHEE", " V.Sacral ")]
    ['RHEEL', 'LFCC', 'RTO', 'LHEE', 'VSACRAL']
    """
    return _SEPARATORS.sub("", str(label).split(":")[-1]).upper()


@dataclass(frozen=True)
class MarkerMap:
    """Which label of a file plays each role.

    Attributes
    ----------
    preset : str
        The preset used (``plug_in_gait``, ``cortex``, ``qualisys``, ``bts``), ``none``
        when no preset label is in the file, or ``map`` when only the explicit map is used.
    detected : bool
        True when the preset was detected from the file's labels (``markers.preset: auto``).
    labels : dict of str to str
        Role (:data:`ROLES`) -> the file's label (as the trial's ``markers`` keys it).
    from_map : tuple of str
        Roles whose label came from the explicit map.
    missing : tuple of str
        Roles that no label of the file plays.
    """

    preset: str
    detected: bool
    labels: dict = field(default_factory=dict)
    from_map: tuple = ()
    missing: tuple = ()

    def summary(self) -> dict:
        """The map as the ingest report and ``gaitstats inspect`` show it."""
        return {"preset": self.preset, "detected": self.detected, "roles": dict(self.labels),
                "from_map": list(self.from_map), "missing": list(self.missing)}


def _candidates(preset: Mapping[str, tuple[str, ...]], role: str) -> tuple[str, ...]:
    if role == "sacrum":
        return preset.get("sacrum", ())
    side, _, name = role.partition("_")
    return tuple(c.replace("{S}", side[0].upper()) for c in preset.get(name, ()))


def _preset_labels(preset: Mapping[str, tuple[str, ...]], by_normal: Mapping[str, str]) -> dict[str, str]:
    out = {}
    for role in ROLES:
        found = next((by_normal[c] for c in _candidates(preset, role) if c in by_normal), None)
        if found is not None:
            out[role] = found
    return out


def find_marker_map(labels, *, preset: str = "auto", explicit: Mapping[str, str] | None = None,
                    source: str = "trial") -> MarkerMap:
    """Find the label of each role among a file's marker labels.

    Parameters
    ----------
    labels : iterable of str
        The file's marker labels (``C3DTrial.markers`` keys; subject prefix removed).
    preset : str, optional
        ``auto`` (the preset whose labels the file has most of; ties go to the first of
        :data:`PRESETS`), a key of :data:`PRESETS`, or ``none`` (the explicit map only).
    explicit : mapping of str to str, optional
        Role -> label, overriding the preset for those roles (config ``markers.map``).
        Labels are matched as :func:`normalized_label` compares them.
    source : str, optional
        File name for messages.

    Returns
    -------
    MarkerMap

    Raises
    ------
    GaitDataError
        An unknown role or preset, or an explicit label the file does not have.

    Examples
    --------
    >>> m = find_marker_map(["L_FCC", "R_FCC", "L_FM2", "R_FM2", "L_IAS", "R_IAS", "L_IPS", "R_IPS"])
    >>> m.preset, m.labels["left_heel"], m.labels["right_toe"]
    ('qualisys', 'L_FCC', 'R_FM2')
    """
    from gaitstats.errors import GaitDataError

    labels = [str(x) for x in labels]
    by_normal: dict[str, str] = {}
    for label in labels:
        by_normal.setdefault(normalized_label(label), label)
    explicit = dict(explicit or {})
    unknown = sorted(set(explicit) - set(ROLES))
    if unknown:
        raise GaitDataError(f"{source}: markers.map names unknown role(s) {unknown}; expected roles from "
                            f"{list(ROLES)}.")
    if preset not in ("auto", "none", *PRESETS):
        raise GaitDataError(f"{source}: markers.preset is {preset!r}; expected auto, none or one of {list(PRESETS)}.")
    chosen: dict[str, str] = {}
    name, detected = preset, False
    if preset == "auto":
        counts = {key: len(_preset_labels(PRESETS[key], by_normal)) for key in PRESETS}
        best = max(counts.values())
        name = next(key for key, n in counts.items() if n == best) if best else "none"
        detected = best > 0
    if name in PRESETS:
        chosen = _preset_labels(PRESETS[name], by_normal)
    for role, label in explicit.items():
        key = normalized_label(label)
        if key not in by_normal:
            raise GaitDataError(f"{source}: markers.map gives {role}: {label!r}, which the file does not have; "
                                f"its markers are {sorted(labels)}.")
        chosen[role] = by_normal[key]
    if name == "none" and explicit:
        name = "map"
    return MarkerMap(preset=name, detected=detected, labels={r: chosen[r] for r in ROLES if r in chosen},
                     from_map=tuple(r for r in ROLES if r in explicit),
                     missing=tuple(r for r in ROLES if r not in chosen))


def canonical_markers(markers: Mapping[str, np.ndarray], marker_map: MarkerMap) -> dict[str, np.ndarray]:
    """The trial's markers with each mapped role also under its canonical label (:data:`CANONICAL_LABELS`).

    A file label that is a canonical label of *another* role than the one it plays is
    dropped (so a Cortex ``LTO``, say, cannot be read as something else), every other
    marker is kept under its own label.

    Examples
    --------
    >>> xyz = np.zeros((2, 3))
    >>> m = find_marker_map(["r heel", "l heel"], preset="bts")
    >>> sorted(canonical_markers({"r heel": xyz, "l heel": xyz}, m))
    ['LHEE', 'RHEE', 'l heel', 'r heel']
    """
    canonical = set(CANONICAL_LABELS.values())
    wanted = {CANONICAL_LABELS[role]: label for role, label in marker_map.labels.items()}
    out = {label: xyz for label, xyz in markers.items()
           if label not in canonical or wanted.get(label, label) == label}
    for target, label in wanted.items():
        out[target] = markers[label]
    return out
