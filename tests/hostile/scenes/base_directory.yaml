# expect: 65 | base: parent scene '.' is not a regular file
base: .
kind: grains
