object:
  mesh: mesh.obj
start: [0, -5, 0]
