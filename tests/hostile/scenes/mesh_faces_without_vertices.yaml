# expect: 74 | faces_without_vertices.obj | mesh
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/faces_without_vertices.obj, scale: 0.001}
