# expect: {file}:2:7: kind: a 'vacuum' scene needs a 'swimmer' section and no grains ('grains', 'pour' or 'bed')
kind: vacuum
time: {duration: 0.1}
