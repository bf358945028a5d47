//! The rapier plant: the simulated TX90 under joint-torque control.
