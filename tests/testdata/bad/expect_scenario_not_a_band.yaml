format: ecaif-expect/1
scenarios:
  paper: {S1a: {ecaif: [0.95, 1.0]}}
  two_objects: {O1: {aif: 0.0}}
