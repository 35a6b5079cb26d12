# expect: 65 | base: parent scene '/dev/null' is not a regular file
base: /dev/null
kind: grains
