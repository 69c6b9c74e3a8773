# AIR-2 and its tank: the physical values the URDF does not hold, with their reasons. No public
# specification of AIR-2 exists, so these are chosen; urdf/air2.urdf holds masses, geometry,
# joint limits, torques and speeds. Loaded as private params of air2_sim and air2_odometry
# (launch/air2_sim.launch); the defaults in the code are the same values (test_air2_plant checks).

# Typical LPG storage spheres are 12-18 m across; 15 m (about 1,770 m^3) is mid-range.
tank_radius: 7.5
# The sphere stands on legs; a ground plane 1.5 m below its bottom catches a robot that falls.
ground_clearance: 1.5
gravity: 9.81
# Polyurethane-coated magnetic wheels on painted steel: mu about 0.5 (Bullet multiplies the two bodies'
# coefficients; the tank has 1, so this is the contact's mu).
friction: 0.5

# Magnetic adhesion per wheel: F = F0 / (1 + (gap/g0)^3), 0 beyond max gap.
adhesion: true
# Sizing: friction must hold twice the weight on a vertical wall, mu * 4 * F0 >= 2 * m * g,
# with m = 10 kg: F0 >= 2 * 10 * 9.81 / (0.5 * 4) = 98.1 N. 150 N gives mu * sum(N) = 300 N = 3.06 m g,
# and the weight's peel-off moment about the lower wheel (10 kg * 9.81 * 0.05 m = 4.9 N m) is small
# against the upper wheel's pull about it (150 N * 0.36 m = 54 N m).
adhesion_peak_force: 150.0
# Permanent-magnet wheels lose pull fast with the air gap: half of it at 5 mm,
adhesion_characteristic_gap: 0.005
# and nothing worth modelling beyond 30 mm (F(30 mm) = 0.7 N).
adhesion_max_gap: 0.03

# A wheel at speed 0 is braked (velocity 0 at the motor's full 3 N m). With 150 solver iterations the
# robot held on the vertical wall creeps 0.09-0.25 mm in 10 s at every heading tried (0-90 degrees);
# holding the wheels' angles by position control instead made it slip and turn at headings between the
# axes (24 mm and 20 degrees in 10 s at 15 degrees), and 50 iterations let the brake creep 2.4 mm/s.
wheel_hold: brake
# PyBullet's gain on the position error when wheel_hold is position (its default).
hold_position_gain: 0.1
# At most 150 iterations per step (the solver stops once converged): the brake and the velocity motors
# need them (the motors reach 1.95 of 2 rad/s at 50 iterations climbing, 2.00 at 150).
solver_iterations: 150

# Start on the equator: the wall is vertical and gravity pulls straight along the surface (the hardest
# place to hold on); heading 0 points the front wheel up the tank.
start_latitude: 0.0
start_heading: 0.0

# Geometry, shared with the odometry and the controllers (the simulator checks it against the URDF):
# wheels of 0.1 m diameter and a cross of 0.36 m between opposite steering axes keep the body's
# 0.24 m square between the wheels.
wheel_radius: 0.05
half_span: 0.18
