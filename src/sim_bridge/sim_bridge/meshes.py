"""The world's obstacles as triangle meshes, to load into the physics as few bodies.

No pybullet here (the meshes are plain arrays).
"""
import numpy as np

_CUBE = np.array([[x, y, z] for x in (-0.5, 0.5) for y in (-0.5, 0.5) for z in (0.0, 1.0)])
_CUBE_FACES = np.array([(0, 3, 1), (0, 2, 3), (4, 5, 7), (4, 7, 6), (0, 1, 5), (0, 5, 4),
                        (2, 7, 3), (2, 6, 7), (0, 4, 6), (0, 6, 2), (1, 3, 7), (1, 7, 5)])


def box_mesh(boxes):
    """Vertices (n, 3) and triangle indices (m,) of a set of boxes, merged in one mesh."""
    if not boxes:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.int32)
    params = np.array([(b.cx, b.cy, b.sx, b.sy, b.yaw, b.height) for b in boxes])
    local = _CUBE[None, :, :] * np.stack([params[:, 2], params[:, 3], params[:, 5]],
                                         axis=1)[:, None, :]
    c, s = np.cos(params[:, 4])[:, None], np.sin(params[:, 4])[:, None]
    verts = np.empty_like(local)
    verts[..., 0] = params[:, 0:1] + c * local[..., 0] - s * local[..., 1]
    verts[..., 1] = params[:, 1:2] + s * local[..., 0] + c * local[..., 1]
    verts[..., 2] = local[..., 2]
    faces = _CUBE_FACES[None] + 8 * np.arange(len(boxes))[:, None, None]
    return verts.reshape(-1, 3), faces.reshape(-1).astype(np.int32)


def cylinder_mesh(cylinders, segments=24):
    """Vertices and indices of upright cylinders approximated by prisms."""
    if not cylinders:
        return np.zeros((0, 3)), np.zeros(0, dtype=np.int32)
    angles = np.linspace(0, 2 * np.pi, segments, endpoint=False)
    verts, faces = [], []
    for k, cyl in enumerate(cylinders):
        base = k * (2 * segments + 2)
        ring = np.stack([cyl.cx + cyl.radius * np.cos(angles),
                         cyl.cy + cyl.radius * np.sin(angles)], axis=1)
        verts.append(np.column_stack([ring, np.zeros(segments)]))
        verts.append(np.column_stack([ring, np.full(segments, cyl.height)]))
        verts.append([[cyl.cx, cyl.cy, 0.0], [cyl.cx, cyl.cy, cyl.height]])
        bottom_c, top_c = base + 2 * segments, base + 2 * segments + 1
        for i in range(segments):
            j = (i + 1) % segments
            b0, b1, t0, t1 = base + i, base + j, base + segments + i, base + segments + j
            faces += [(b0, b1, t1), (b0, t1, t0), (bottom_c, b1, b0), (top_c, t0, t1)]
    return np.vstack(verts), np.asarray(faces, dtype=np.int32).reshape(-1)


def merge_meshes(*meshes):
    """Concatenate (vertices, indices) pairs into one mesh."""
    verts, faces, offset = [], [], 0
    for v, f in meshes:
        verts.append(np.asarray(v, dtype=float).reshape(-1, 3))
        faces.append(np.asarray(f, dtype=np.int32) + offset)
        offset += len(verts[-1])
    return np.vstack(verts), np.concatenate(faces)
