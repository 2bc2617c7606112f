"""Nature flags of view-map elements, with Freestyle's values.

Vertex natures (``POINT`` … ``CUSP``) and edge natures (``NO_FEATURE`` … ``EDGE_MARK``) are
bit masks; ``INTERSECTION`` (lines where surfaces cross) is linework's addition.
"""

POINT = 0
S_VERTEX = 1
VIEW_VERTEX = 2
NON_T_VERTEX = 4
T_VERTEX = 8
CUSP = 16

NO_FEATURE = 0
SILHOUETTE = 1
BORDER = 2
CREASE = 4
RIDGE = 8
VALLEY = 16
SUGGESTIVE_CONTOUR = 32
MATERIAL_BOUNDARY = 64
EDGE_MARK = 128
INTERSECTION = 256

EDGE_NATURES = {
    "SILHOUETTE": SILHOUETTE,
    "BORDER": BORDER,
    "CREASE": CREASE,
    "RIDGE": RIDGE,
    "VALLEY": VALLEY,
    "SUGGESTIVE_CONTOUR": SUGGESTIVE_CONTOUR,
    "MATERIAL_BOUNDARY": MATERIAL_BOUNDARY,
    "EDGE_MARK": EDGE_MARK,
    "INTERSECTION": INTERSECTION,
}


def nature_names(mask):
    """Names of the edge-nature bits set in ``mask``, lowest bit first.

    Parameters
    ----------
    mask : int

    Returns
    -------
    list of str
    """
    mask = int(mask)
    return [name for name, bit in EDGE_NATURES.items() if mask & bit]
