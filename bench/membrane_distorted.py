#!/usr/bin/env python3
# Deck for bitwise checks of the membrane kernel (bench/README.md, mem21): a 40 x 40 sheet of
# shell_membrane elements with nodes moved randomly (20 % of the edge in the plane, 10 % out of
# it), every 7th element a triangle, random nodal velocities (+-5 m/s), the left half MAT_001
# (spin-corrected stress), the right half MAT_002 AOPT 0 with IHQ 4; nodout and elout histories.
# Usage: bench/membrane_distorted.py OUT.k, then `weft run OUT.k --out DIR` with two builds (and
# --threads 1 / 2) and cmp DIR/{glstat,matsum,nodout,elout}.csv.
import random
import sys
random.seed(7)
N=40; h=2.5e-4
L=[]
L.append("*KEYWORD\n*CONTROL_TERMINATION\n0.0,2000")
L.append("*PART\niso\n1,1,1\n*SECTION_SHELL\n1,2,1.0,1\n1e-4,1e-4,1e-4,1e-4\n*MAT_ELASTIC\n1,1440,90e9,0.3")
L.append("*PART\northo\n2,2,2,0,2\n*SECTION_SHELL\n2,2,1.0,1\n1e-4,1e-4,1e-4,1e-4")
L.append("*MAT_ORTHOTROPIC_ELASTIC\n2,1440,9e10,2e10,2e10,0.1,0.1,0.1\n2e9,2e9,2e9,0\n0,0,0,1,0,0\n0,0,0,0,0,0,0")
L.append("*HOURGLASS\n2,4,0.1")
L.append("*NODE")
nid=lambda i,j: j*(N+1)+i+1
for j in range(N+1):
  for i in range(N+1):
    x=i*h+random.uniform(-0.2,0.2)*h; y=j*h+random.uniform(-0.2,0.2)*h; z=random.uniform(-0.1,0.1)*h
    L.append("%d,%.17g,%.17g,%.17g,0,0"%(nid(i,j),x,y,z))
L.append("*ELEMENT_SHELL")
e=0
for j in range(N):
  for i in range(N):
    e+=1
    p=1 if i<N//2 else 2
    n=[nid(i,j),nid(i+1,j),nid(i+1,j+1),nid(i,j+1)]
    if e%7==0: n[3]=n[2]
    L.append("%d,%d,%d,%d,%d,%d"%(e,p,*n))
L.append("*INITIAL_VELOCITY_NODE")
for j in range(N+1):
  for i in range(N+1):
    L.append("%d,%.6g,%.6g,%.6g"%(nid(i,j),random.uniform(-5,5),random.uniform(-5,5),random.uniform(-5,5)))
L.append("*DATABASE_NODOUT\n1e-7\n*DATABASE_HISTORY_NODE\n1,100,841,1681")
L.append("*DATABASE_ELOUT\n1e-7\n*DATABASE_HISTORY_SHELL\n1,20,800,1600")
L.append("*END")
open(sys.argv[1], "w").write("\n".join(L)+"\n")
