"""The pneumatic muscle: the plant core, the interface contract and the simulator node."""
