"""drake_smc: sliding-mode control strategies for robotic systems as tested Drake diagrams.

The specification is the thesis "Sliding Mode Control Strategies for Robotic Systems" (2015):
the 4-DOF Barrett WAM (ch. 4-5), the MRI-guided micro-robot (ch. 2-3) and the optimal SMC from a
single-network adaptive critic (ch. 6). All quantities are SI inside the package.
"""

__version__ = "0.1.0"
