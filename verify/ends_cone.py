#!/usr/bin/env python3
"""The cone behind verify/ends.c, check 4 (sympy): the radial Stokes flow in a cone of half
angle s, u_r = C (cos^2 theta - cos^2 s) / r^2 about the apex, solves Stokes with the pressure
printed here; its flux Q and its mean pressure over a plane section z = Z give the factor k(s)
by which the exact pressure drop between any two sections exceeds lubrication's
8 eta Q / pi int R^-4 dz (R = Z tan s).  Prints k(s) - 1 at 1 and 5 degrees."""
import sympy as sp

z, rho, C, s, eta, Z = sp.symbols('z rho C s eta Z', positive=True)
r = sp.sqrt(z**2 + rho**2)
ur = C * ((z / r)**2 - sp.cos(s)**2) / r**2
uz, urho = ur * z / r, ur * rho / r
lap = lambda f: sp.diff(f, z, 2) + sp.diff(f, rho, 2) + sp.diff(f, rho) / rho
p = sp.simplify(sp.integrate(sp.simplify(eta * lap(uz)), z))            # d_z p = eta Lap u_z
assert sp.simplify(sp.diff(p, rho) - eta * (lap(urho) - urho / rho**2)) == 0
assert sp.simplify(sp.diff(uz, z) + sp.diff(urho, rho) + urho / rho) == 0
th = sp.symbols('theta')
Q = 2 * sp.pi * C * sp.integrate((sp.cos(th)**2 - sp.cos(s)**2) * sp.sin(th), (th, 0, s))
R = Z * sp.tan(s)
pmean = sp.simplify(sp.integrate(p.subs(z, Z) * 2 * sp.pi * rho, (rho, 0, R)) / (sp.pi * R**2))
lub = 8 * eta * Q / sp.pi / (3 * sp.tan(s)**4)       # lubrication: p = lub / Z^3 + const
k = sp.simplify(pmean * Z**3 / lub)
print('p =', p)
print('Q =', sp.factor(sp.simplify(Q)))
print('mean p over z = Z:', pmean)
print('k(s) =', k)
print('k(s) =', sp.series(k, s, 0, 6))
for deg in (1, 5):
    print(f'{deg} deg: k - 1 = {sp.N(k.subs(s, sp.pi * deg / 180) - 1, 6)}')
