# expect: 65 | base: parent scene '/dev/zero' is not a regular file
base: /dev/zero
kind: grains
