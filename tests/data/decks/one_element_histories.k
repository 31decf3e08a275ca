*KEYWORD
$ Written for weft's corpus: the output keywords of one-element test decks
$ (*DATABASE_HISTORY_NODE_ID, _SOLID_SET, _SHELL, ELOUT, NODOUT, SLEOUT, *PART_CONTACT)
$ on a hexahedron pressed onto a shell by a prescribed velocity. Units mm, ms, kg, kN, GPa.
*TITLE
one hexahedron and one shell: every history file
*CONTROL_TERMINATION
$#   endtim    endcyc     dtmin    endeng    endmas
       0.1
*CONTROL_TIMESTEP
$#   dtinit    tssfac      isdo    tslimt     dt2ms      lctm     erode     ms1st
       0.0       0.9
*DATABASE_GLSTAT
$#       dt    binary      lcur     ioopt
     0.005         1
*DATABASE_MATSUM
$#       dt    binary      lcur     ioopt
     0.005         1
*DATABASE_BINARY_D3PLOT
$#       dt      lcdt      beam     npltc    psetid
      0.01
*DATABASE_ELOUT
$#       dt    binary      lcur     ioopt
     0.005         1
*DATABASE_NODOUT
$#       dt    binary      lcur     ioopt
     0.005         1
*DATABASE_SLEOUT
$#       dt    binary      lcur     ioopt
     0.005         1
*DATABASE_RCFORC
$#       dt    binary      lcur     ioopt
     0.005         1
*PART_CONTACT
shell
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         1         1         1         0         0         0         0         0
$#      fs        fd        dc        vc      optt       sft       ssf    cparm8
       0.2       0.2       0.0       0.0       0.0       1.0       1.0       0.0
*PART
block
$#     pid     secid       mid     eosid      hgid      grav    adpopt      tmid
         2         2         1         0         0         0         0         0
*SECTION_SHELL
$#    secid    elform      shrf       nip     propt   qr/irid     icomp     setyp
         1         2       1.0         2       1.0         0         0         1
       0.5       0.5       0.5       0.5
*SECTION_SOLID
$#    secid    elform       aet
         2         1         0
*MAT_ELASTIC
$#      mid        ro         e        pr
         1 7.850e-06     210.0       0.3
*SET_NODE_LIST
$#     sid       da1       da2       da3       da4    solver
         1       0.0       0.0       0.0       0.0      MECH
         1         2         3         4
*SET_NODE_LIST
$#     sid       da1       da2       da3       da4    solver
         2       0.0       0.0       0.0       0.0      MECH
         9        11        10        12
*BOUNDARY_SPC_SET
$#     nsid       cid      dofx      dofy      dofz     dofrx     dofry     dofrz
         1         0         1         1         1         1         1         1
*BOUNDARY_PRESCRIBED_MOTION_SET
$#     nsid       dof       vad      lcid        sf       vid     death     birth
         2         3         0         1      -1.0
*DEFINE_CURVE
$#     lcid      sidr       sfa       sfo      offa      offo
         1
                 0.0                 0.0
                0.01                 1.0
                 1.0                 1.0
*SET_SOLID
         1
        11
*DATABASE_HISTORY_SOLID_SET
$#      id1
         1
*DATABASE_HISTORY_SHELL
$#      id1
         1
*DATABASE_HISTORY_NODE_ID
$#       id                                                 heading
         5block corner
*CONTACT_AUTOMATIC_SURFACE_TO_SURFACE_ID
$#      cid                                                                 title
         5block on shell
         2         1         3         3         0         0         0         0
       0.2       0.2       0.0       0.0       0.0         0       0.0       0.0
       1.0       1.0       0.0       0.0       1.0       1.0       1.0       1.0
*NODE
$#   nid               x               y               z      tc      rc
       1               0               0               0       0       0
       2              10               0               0       0       0
       3               0              10               0       0       0
       4              10              10               0       0       0
       5               3               3             0.3       0       0
       6               7               3             0.3       0       0
       7               3               7             0.3       0       0
       8               7               7             0.3       0       0
       9               3               3             4.3       0       0
      10               7               3             4.3       0       0
      11               3               7             4.3       0       0
      12               7               7             4.3       0       0
*ELEMENT_SOLID
$#   eid     pid      n1      n2      n3      n4      n5      n6      n7      n8
      11       2       5       6       8       7       9      10      12      11
*ELEMENT_SHELL
$#   eid     pid      n1      n2      n3      n4
       1       1       1       2       4       3
*END
