object: {mesh: mesh.obj}
ground: {mesh: mesh.obj, scale: 3, rpy: [0, 0, 0]}
start: [1e1, 2, -3.1]
