"""Drawing a mesh for the Python examples: matplotlib's 3D axes, the
triangles in given colours, seen from a direction with y up (as scanned
meshes usually are), painter-sorted by matplotlib."""
import matplotlib

matplotlib.use("Agg")  # files only, no display
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from mpl_toolkits.mplot3d.art3d import Poly3DCollection  # noqa: E402


def draw(corners, colours, centre, half, towards_eye, zoom):
    """A figure with the triangles `corners` (t, 3, 3) in `colours` (t, 3 or
    4), framing the cube of half-size `half` about `centre`; returns (figure,
    axes)."""
    figure = plt.figure(figsize=(6.4, 6.4), dpi=100)
    axes = figure.add_subplot(projection="3d")
    # Edges in the face colour hide the antialiasing seams between triangles.
    axes.add_collection3d(Poly3DCollection(corners, facecolors=colours, edgecolors=colours, linewidths=0.3))
    for axis, set_limits in enumerate((axes.set_xlim, axes.set_ylim, axes.set_zlim)):
        set_limits(centre[axis] - half, centre[axis] + half)
    view = np.asarray(towards_eye, dtype=float) / np.linalg.norm(towards_eye)
    # vertical_axis="y": elevation from the y axis' plane, azimuth around y.
    axes.view_init(elev=np.degrees(np.arcsin(np.clip(view[1], -1, 1))), azim=np.degrees(np.arctan2(view[0], view[2])),
                   vertical_axis="y")
    axes.set_box_aspect((1, 1, 1), zoom=zoom)
    axes.set_axis_off()
    return figure, axes


def save(figure, out):
    out.parent.mkdir(parents=True, exist_ok=True)
    figure.savefig(out)
