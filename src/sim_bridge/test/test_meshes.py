"""The obstacles as one mesh: box and cylinder meshes and their merge."""
import numpy as np

from sim_bridge.meshes import box_mesh, cylinder_mesh, merge_meshes
from teleop_common.world import Box, Cylinder


def test_meshes_have_expected_sizes():
    verts, idx = box_mesh([Box(0, 0, 1, 1, 0.3, 2.0), Box(3, 0, 1, 2)])
    assert verts.shape == (16, 3) and idx.shape == (72,)
    assert verts[:, 2].max() == 2.0 and verts[:, 2].min() == 0.0
    cverts, cidx = cylinder_mesh([Cylinder(0, 0, 0.5)], segments=12)
    assert cverts.shape == (26, 3) and cidx.shape == (12 * 4 * 3,)
    radii = np.hypot(cverts[:24, 0], cverts[:24, 1])
    assert np.allclose(radii, 0.5)
    mverts, midx = merge_meshes((verts, idx), (cverts, cidx))
    assert len(mverts) == 42 and midx.max() == 41
