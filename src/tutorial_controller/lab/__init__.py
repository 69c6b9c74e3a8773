"""What is not the runtime: the demo, the experiments, the benches, live_plot, export_fll, the stock baseline
server and the helpers that start masters and launches for them. Nothing outside lab/ imports it."""
