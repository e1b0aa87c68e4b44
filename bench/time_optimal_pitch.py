#!/usr/bin/env python3
# Physical limit for problems/helicopter_pitch.toml (tuner/README.md): the
# minimum time in which ANY controller with |V_p| <= Vmax brings the pitch axis from a start
# (theta0, omega0) of the box to rest at 0, yaw at rest (its couplings neglected). Pitch dynamics
# of eq. (29) with Table 1's constants:
#   theta'' = (-B_p theta' + (M_y g d2 - M_p g d1) cos theta + K_pp V_p) / J_p.
# Minimum-time control of this second-order plant with real eigenvalues (0, -B_p/J_p) is
# bang-bang with at most one switch; the switch time is found by bisection on the final angle
# (RK4, h = 1e-5), jumps of the shooting function rejected. Pure Python (no SciPy), ~1 min.
# Usage: bench/time_optimal_pitch.py [Vmax]   (default 4.7167, helicopter_pitch.toml's u_max)
import math
Kpp,Bp,Jp,Mp,My,d1,d2,g=0.204,0.8,0.0384,0.633,0.667,0.186,0.186,9.8
G=(My*g*d2-Mp*g*d1)
def f(th,om,V): return om,(-Bp*om+G*math.cos(th)+Kpp*V)/Jp
def step(th,om,V,h):
    k1=f(th,om,V);k2=f(th+h/2*k1[0],om+h/2*k1[1],V);k3=f(th+h/2*k2[0],om+h/2*k2[1],V);k4=f(th+h*k3[0],om+h*k3[1],V)
    return th+h/6*(k1[0]+2*k2[0]+2*k3[0]+k4[0]),om+h/6*(k1[1]+2*k2[1]+2*k3[1]+k4[1])
H=1e-5
def run(th0,om0,s,t1,Vmax):
    th,om,t=th0,om0,0.0
    while t<t1: th,om=step(th,om,s*Vmax,H); t+=H
    # second arc until omega changes sign (comes to rest)
    s2=-s
    while True:
        th2,om2=step(th,om,s2*Vmax,H)
        if om2*om<=0 or t>5: return th2,t+H
        th,om,t=th2,om2,t+H
def tmin(th0,om0,Vmax):
    best=None
    for s in (-1,1):
        lo,hi=0.0,2.0
        flo=run(th0,om0,s,lo,Vmax)[0]; fhi=run(th0,om0,s,hi,Vmax)[0]
        if flo*fhi>0: continue
        for _ in range(40):
            mid=(lo+hi)/2; fm=run(th0,om0,s,mid,Vmax)[0]
            if fm*flo>0: lo,flo=mid,fm
            else: hi=mid
        thf,T=run(th0,om0,s,hi,Vmax)
        if abs(thf)>1e-3 or T>4: continue  # a jump of the shooting function, not a root
        best=T if best is None else min(best,T)
    return best
import sys
V=float(sys.argv[1]) if len(sys.argv)>1 else 4.7167
worst=0
for th0 in (-0.5,0,0.5):
    for om0 in (-1,0,1):
        if th0==0 and om0==0: continue
        T=tmin(th0,om0,V); worst=max(worst,T or 0); print(th0,om0,round(T,4) if T else None)
print("worst",round(worst,4))
