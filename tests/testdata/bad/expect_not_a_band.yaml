format: ecaif-expect/1
cases:
  S1a: {ecaif: 0.95}
