# expect: {file}:2:7: kind: a 'drag' scene needs a 'drag' section and a 'bed' section (a bed file written by a 'bed' scene), and no 'swimmer'
kind: drag
drag:
  depth: 0.05
