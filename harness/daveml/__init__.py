"""DAVE-ML (ANSI/AIAA S-119) models: read, evaluated, and converted to the
JSBSim aircraft file every engine flies.

  model     a DAVE-ML file read strictly into a Model (DaveMLError otherwise)
  evaluate  the model evaluated as S-119 defines it, directly
  jsbsim    the models of one vehicle written as one JSBSim aircraft file
"""
