# methods must be a map of name -> entry, not a list.
methods:
  - cv
  - sau
