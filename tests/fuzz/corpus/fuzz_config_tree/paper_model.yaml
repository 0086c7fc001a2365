# The paper's model (SPEC §2 exactly): `vantage simulate --config docs/paper_model.yaml` or
# `vantage experiments compare --config docs/paper_model.yaml`. Keys not given keep their defaults.
map:
  clear_void_rays: false  # SPEC §1 step 3: void rays do not update the map
ig:
  model: paper            # every voxel attenuates by (1 - P_o) and adds its entropy
  unknown_low: 0.2        # Isler et al.'s band
  unknown_high: 0.8
  frontier_weight:
    near: 0
    far: 0                # no range weight: every ray counts the same
  ground_occludes: false  # rays may pass under the terrain
goals:
  enabled: false          # candidates only from the RRT in the elevation window
