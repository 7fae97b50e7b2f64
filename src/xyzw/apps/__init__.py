"""What is built on the public API: the command, the demo, rendering, plots, mesh and point-file I/O."""
