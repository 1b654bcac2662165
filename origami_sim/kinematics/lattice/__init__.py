"""The n² lattice's own kinematics: the references only this producer has.

* :mod:`.forward` -- closed-form forward kinematics for any n, pattern and pivot gaps;
* :mod:`.branches` -- the 2^(n-1) branches at flat, folding ranges, the lattice as a generic
  mechanism;
* :mod:`.interference` -- closed-form plate interference of thick, bevelled plates;
* :mod:`.nine_plate` -- the paper's n = 3 closed forms (derived and as printed) and its
  Table 2 transform chain;
* :mod:`.constraints`, :mod:`.continuation` -- the paper's vertex-coordinate constraint
  Jacobian and numerical path following on it;
* :mod:`.compare` -- measured fold angles against the closed form (error at the measured drive,
  distance to the branch);
* :mod:`.analysis` -- what ``origami-sim analyze`` reports for a lattice.

Pure NumPy/SciPy. The generic kinematics (:mod:`origami_sim.kinematics.rigid`, ``compliant``,
``contact``) imports nothing from here.
"""
