# A gas station (osrf/gazebo_models "Gas Station"): shop, forecourt, a canopy open underneath and a 9 m
# sign pole, 20.6 × 30.0 × 9.0 m, alone on flat ground. The robot starts off the north-east corner of
# its forecourt, facing south-west (3.5 m outside its box). Mesh:
# scenes/models/gas_station/gas_station.dae.bz2 (CC-BY-3.0, see PROVENANCE.txt).
name: gas_station
attribution: Gas Station by Cole Biesemeyer and Nate Koenig (osrf/gazebo_models, CC-BY-3.0; see scenes/models/gas_station/PROVENANCE.txt)
object:
  mesh: ../models/gas_station/gas_station.dae.bz2
ground:
  height: 0
roi_margin: 1
start: [12.8, 8.3, -2.2027]
