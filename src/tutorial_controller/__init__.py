"""tutorial_controller: ActionLib servo and AIR-2 controllers, their simulators and tools."""
