name: seed
attribution: "test"
object:
  mesh: mesh.obj
  scale: [1, 2, 0.5]
  position: [0, 0, 0.1]
  rpy: [0, 0, 1.57]
surroundings:
  - mesh: mesh.obj
    walkable: true
    scale: 0.5
  - {mesh: mesh.obj, position: [4, 0, 0]}
ground:
  height: -0.25
roi_margin: 1.5
start: [-6, 0, 0.0]
