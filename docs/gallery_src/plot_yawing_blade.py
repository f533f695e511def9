"""
A yawing blade: the reduced solid under precession
==================================================

``yawing_blade.toml``: a stiff blade spinning at 5 rad/s while the rotor yaws at 0.5 rad/s
(``motion.kind = "precession"``). The gyroscopic moment of the yaw bends the blade out of its plane of
rotation once per revolution: the quasi-static 1/rev flap is ``11 rho A p Omega L^5 / (60 EI)`` (linear
strain), 0.54 % short on the solid, 0.56 % with the reduced model. The page runs ``--model reduced`` (a few
coordinates on the scene's solid mesh) over the whole 0-3.5 s; the full solid takes about 20 s.
"""

import flexdyn

scene = flexdyn.load_scene("yawing_blade.toml", overrides=["output.plot=false"])
blade = flexdyn.run(scene, model="reduced", progress=False)
print(blade)
fig = blade.plot()
