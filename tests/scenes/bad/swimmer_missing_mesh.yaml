# expect: {file}:4:9: swimmer.mesh: file 'nothere.obj' not found (looked for {dir}/nothere.obj)
kind: rft
swimmer:
  mesh: nothere.obj
rft: {}
