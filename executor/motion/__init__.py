"""Motion primitives: the motion → family-and-roles table (:mod:`.families`), the gripper driver
(:mod:`.driver`), seeded physical perturbations (:mod:`.perturb`) and the primitives with the checks that
measure their effect (:mod:`.primitives`, :mod:`.transfer`, :mod:`.tooling`, :mod:`.appliance`)."""
