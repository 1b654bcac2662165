"""Pure-NumPy kinematics of the n²-plate mechanism; nothing here imports mujoco.

Three independent routes to the same motion:

* :mod:`.forward` -- closed-form forward kinematics for any n, pattern and pivot gaps;
* :mod:`.nine_plate` -- the paper's n = 3 closed forms (derived and as printed) and its
  Table 2 transform chain;
* :mod:`.continuation` -- numerical path following on the constraint equations of
  :mod:`.constraints`, over any generic triangulated mechanism.
"""
