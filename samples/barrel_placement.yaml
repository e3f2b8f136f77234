# Placement of the barrel sample's part frame on ACME (base frame {0}), mm and deg: the crown line
# under the nose at home (X-Y centre of the workspace), at the height where the nose meets the panel
# (TCP z = -27.75 mm, d1 = 30 mm); the barrel's axis along y0, so its normals lean along x0.
translation_mm: [294.4, 285.47, -27.75]
rotation_rpy_deg: [0.0, 0.0, 0.0]
