# expect: 74 | huge_vertex.obj | vertex
kind: vacuum
time: {duration: 0.01}
swimmer: {mesh: ../meshes/huge_vertex.obj, scale: 0.001}
