"""Sweeps over poses and designs: the sweep, the kept worker pool, transport, workload."""
