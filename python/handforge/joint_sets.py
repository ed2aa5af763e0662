"""The public datasets' joint orders as tables over the canonical 21 joints, exactly as
render/hand/joint_sets.cpp defines them (docs/design.md §4): each dataset joint is a weighted sum of
canonical joints (weights summing to 1), applied in the listed order so that the results match
the C++ ones bit for bit."""
from handforge.skeleton import JOINT_NAMES

_J = {name: i for i, name in enumerate(JOINT_NAMES)}
_FINGERS = ("thumb", "index", "middle", "ring", "little")


def _root(finger):
    """Canonical index of a finger's first joint (MCP; the thumb's CMC)."""
    return 1 + 4 * _FINGERS.index(finger)


def _icvl16():
    # labels.txt: palm (the wrist), then thumb, index, middle, ring, pinky: root (MCP, the thumb's
    # too), mid (PIP, thumb IP), tip.
    table = [[(_J["wrist"], 1.0)]]
    for finger in _FINGERS:
        r = _root(finger)
        joints = (r + 1, r + 2, r + 3) if finger == "thumb" else (r, r + 1, r + 3)
        table += [[(j, 1.0)] for j in joints]
    return table


def _nyu36():
    # joint_data.mat: per finger F1 pinky, F2 ring, F3 middle, F4 index, TH thumb from the tip:
    # tip, DIP, midway DIP-PIP, PIP, MCP, a third of the way MCP -> wrist (the thumb shifted one
    # joint), then PALM_1..6.
    wrist = _J["wrist"]
    table = []
    for finger in ("little", "ring", "middle", "index", "thumb"):
        mcp = _root(finger)
        pip, dip, tip = mcp + 1, mcp + 2, mcp + 3
        table += [[(tip, 1.0)], [(dip, 1.0)], [(dip, 0.5), (pip, 0.5)], [(pip, 1.0)], [(mcp, 1.0)],
                  [(mcp, 2.0 / 3.0), (wrist, 1.0 / 3.0)]]
    index_mcp, middle_mcp, ring_mcp, little_mcp = (_J[f + "_mcp"] for f in ("index", "middle", "ring", "little"))
    table += [
        [(wrist, 1.0), (little_mcp, 0.3), (index_mcp, -0.3)],   # PALM_1 ulnar wrist point
        [(wrist, 1.0), (index_mcp, 0.3), (little_mcp, -0.3)],   # PALM_2 radial wrist point
        [(wrist, 0.5), (index_mcp, 0.125), (middle_mcp, 0.125), (ring_mcp, 0.125), (little_mcp, 0.125)],
        [(wrist, 0.5), (little_mcp, 0.5)],                      # PALM_4
        [(wrist, 0.5), (index_mcp, 0.5)],                       # PALM_5
        [(wrist, 1.0)],                                         # PALM_6
    ]
    return table


def _nyu14():
    # The 14 of the 36 points public NYU evaluations score.
    nyu36 = _nyu36()
    return [nyu36[i] for i in (0, 3, 6, 9, 12, 15, 18, 21, 24, 25, 27, 30, 31, 32)]


def _msra21():
    # joint.txt: wrist, then index, middle, ring, little, thumb: mcp pip dip tip (thumb: CMC MCP IP tip).
    table = [[(_J["wrist"], 1.0)]]
    for finger in ("index", "middle", "ring", "little", "thumb"):
        table += [[(_root(finger) + k, 1.0)] for k in range(4)]
    return table


# HANDS 2017 / BigHand2.2M Training_Annotation.txt: wrist, the five MCPs (thumb: its CMC), then PIP,
# DIP, TIP of each finger (thumb: MCP, IP, tip), fingers thumb, index, middle, ring, pinky.
HANDS21_TO_CANONICAL = (0, 1, 5, 9, 13, 17, 2, 3, 4, 6, 7, 8, 10, 11, 12, 14, 15, 16, 18, 19, 20)


def _hands21():
    return [[(j, 1.0)] for j in HANDS21_TO_CANONICAL]


JOINT_SETS = {"icvl16": _icvl16(), "nyu14": _nyu14(), "msra21": _msra21(), "hands21": _hands21()}


def map_joints(table, xyz):
    """The dataset joints, in its order, of 21 canonical joints xyz (a sequence of 3-vectors)."""
    out = []
    for terms in table:
        p = [0.0, 0.0, 0.0]
        for joint, weight in terms:
            p = [p[k] + weight * float(xyz[joint][k]) for k in range(3)]
        out.append(p)
    return out
