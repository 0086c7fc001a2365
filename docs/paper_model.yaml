# The paper's model (SPEC §2 exactly): `vantage simulate --config docs/paper_model.yaml` or
# `vantage experiments compare --config docs/paper_model.yaml`. Keys not given keep their defaults.
map:
  clear_void_rays: false  # SPEC §1 step 3: void rays do not update the map
  clear_through_roi: false  # SPEC §1 step 3: the ROI is OctoMap's bounding-box limit, returns beyond it are dropped
ig:
  model: paper            # every voxel attenuates by (1 - P_o) and adds its entropy
  unknown_low: 0.2        # Isler et al.'s band
  unknown_high: 0.8
  endpoint_information: true  # the occupied endpoint adds V·H(P_o) (SPEC §2)
  frontier_weight:
    near: 0
    far: 0                # no range weight: every ray counts the same
  ground_occludes: false  # rays may pass under the terrain
goals:
  enabled: false          # candidates only from the RRT in the elevation window
termination:
  growth: 0               # Eq. 10 alone: the utility threshold ends the mission
