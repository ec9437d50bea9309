!----------------------------------------------------------------------
! AUTO-07p equations file for the cross-check of bifctl (tests/auto07p):
! the HP115 lateral wing-rock model exactly as in models/hp115.toml
! (rigid-body inertia coupling with the denominator Ix*Iz - Ixz^2, dynamic
! pressure qbar_factor*rho*V^2 with qbar_factor = 0.5, control inputs
! dCl = dCn = 0), written out by hand from the TOML file so that bifctl's
! expression parser is not involved. States U = (beta, p, r, phi); the
! AUTO parameters are PAR(1) = alpha and PAR(2) = n3 (2.65 from STPNT, the
! second parameter of the curves of cycle bifurcations), all other values
! are the defaults of models/hp115.toml. The Jacobian is analytic (JAC = 1
! in c.hp115), DFDP filled for both parameters.
!----------------------------------------------------------------------
MODULE HP115_CONSTANTS
  IMPLICIT NONE
  DOUBLE PRECISION, PARAMETER :: RHO = 0.906D0, V = 71.25D0, M = 2154D0
  ! S_REF is `s` (the reference length), S_WING is `S` (the wing area):
  ! Fortran does not tell the two names apart.
  DOUBLE PRECISION, PARAMETER :: S_REF = 3.05D0, S_WING = 40.18D0
  DOUBLE PRECISION, PARAMETER :: IX = 2182D0, IZ = 25430D0, IXZ = 1615D0
  DOUBLE PRECISION, PARAMETER :: G = 9.81D0
  DOUBLE PRECISION, PARAMETER :: Y1 = -0.191D0, Y3 = -1.958D0
  DOUBLE PRECISION, PARAMETER :: L1 = -0.184D0, L3 = 0.0D0
  DOUBLE PRECISION, PARAMETER :: N1 = 0.07D0
  DOUBLE PRECISION, PARAMETER :: QBAR_FACTOR = 0.5D0
  DOUBLE PRECISION, PARAMETER :: D_CL = 0.0D0, D_CN = 0.0D0
END MODULE HP115_CONSTANTS

SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  USE HP115_CONSTANTS
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)
  DOUBLE PRECISION :: ALPHA, N3, BETA, P, R, PHI
  DOUBLE PRECISION :: YP, LP, NP, YR, LR, NR, CY, CL, CN
  DOUBLE PRECISION :: QS, L, N, INERTIA_DET, K
  DOUBLE PRECISION :: GCY(4), GCL(4), GCN(4), ACY, ACL, ACN
  INTEGER :: J

  ALPHA = PAR(1)
  N3 = PAR(2)
  BETA = U(1)
  P = U(2)
  R = U(3)
  PHI = U(4)

  ! [definitions] of models/hp115.toml.
  YP = 0.014D0 + 0.505D0*ALPHA - 0.47D0*ALPHA**2
  LP = -0.132D0 + 0.08D0*ALPHA
  NP = 0.0125D0*ALPHA - 0.938D0*ALPHA**2
  YR = 0.0D0
  LR = 0.006D0 + 0.54D0*ALPHA
  NR = -0.351D0 - 0.089D0*ALPHA
  CY = Y1*BETA + Y3*BETA**3 + YP*P*S_REF/V + YR*R*S_REF/V
  CL = L1*BETA + L3*BETA**3 + LP*P*S_REF/V + LR*R*S_REF/V + D_CL
  CN = N1*BETA + N3*BETA**3 + NP*P*S_REF/V + NR*R*S_REF/V + D_CN
  QS = QBAR_FACTOR*RHO*V**2*S_WING
  L = QS*S_REF*CL
  N = QS*S_REF*CN
  INERTIA_DET = IX*IZ - IXZ**2
  K = QBAR_FACTOR*RHO*S_WING*V/M

  ! [equations] of models/hp115.toml.
  F(1) = SIN(ALPHA)*P - COS(ALPHA)*R + G*COS(ALPHA)/V*PHI + K*CY
  F(2) = (IZ*L + IXZ*N)/INERTIA_DET
  F(3) = (IX*N + IXZ*L)/INERTIA_DET
  F(4) = P + TAN(ALPHA)*R
  IF (IJAC == 0) RETURN

  ! Gradients of Cy, Cl, Cn in (beta, p, r, phi).
  GCY = (/ Y1 + 3*Y3*BETA**2, YP*S_REF/V, YR*S_REF/V, 0.0D0 /)
  GCL = (/ L1 + 3*L3*BETA**2, LP*S_REF/V, LR*S_REF/V, 0.0D0 /)
  GCN = (/ N1 + 3*N3*BETA**2, NP*S_REF/V, NR*S_REF/V, 0.0D0 /)
  DO J = 1, 4
    DFDU(1, J) = K*GCY(J)
    DFDU(2, J) = QS*S_REF*(IZ*GCL(J) + IXZ*GCN(J))/INERTIA_DET
    DFDU(3, J) = QS*S_REF*(IX*GCN(J) + IXZ*GCL(J))/INERTIA_DET
    DFDU(4, J) = 0.0D0
  END DO
  DFDU(1, 2) = DFDU(1, 2) + SIN(ALPHA)
  DFDU(1, 3) = DFDU(1, 3) - COS(ALPHA)
  DFDU(1, 4) = DFDU(1, 4) + G*COS(ALPHA)/V
  DFDU(4, 2) = 1.0D0
  DFDU(4, 3) = TAN(ALPHA)
  IF (IJAC == 1) RETURN

  ! Derivatives in alpha: d/dalpha of Cy, Cl, Cn through the rate derivatives.
  ACY = (0.505D0 - 0.94D0*ALPHA)*P*S_REF/V
  ACL = 0.08D0*P*S_REF/V + 0.54D0*R*S_REF/V
  ACN = (0.0125D0 - 1.876D0*ALPHA)*P*S_REF/V - 0.089D0*R*S_REF/V
  DFDP(1, 1) = COS(ALPHA)*P + SIN(ALPHA)*R - G*SIN(ALPHA)/V*PHI + K*ACY
  DFDP(2, 1) = QS*S_REF*(IZ*ACL + IXZ*ACN)/INERTIA_DET
  DFDP(3, 1) = QS*S_REF*(IX*ACN + IXZ*ACL)/INERTIA_DET
  DFDP(4, 1) = R/COS(ALPHA)**2
  ! In n3: Cn through N3*beta^3.
  DFDP(1, 2) = 0.0D0
  DFDP(2, 2) = QS*S_REF*IXZ*BETA**3/INERTIA_DET
  DFDP(3, 2) = QS*S_REF*IX*BETA**3/INERTIA_DET
  DFDP(4, 2) = 0.0D0
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM, U, PAR, T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T

  PAR(1) = 0.05D0
  PAR(2) = 2.65D0
  U = 0.0D0
END SUBROUTINE STPNT

! Not used for equilibria, but AUTO links against them.
SUBROUTINE BCND
END SUBROUTINE BCND

SUBROUTINE ICND
END SUBROUTINE ICND

SUBROUTINE FOPT
END SUBROUTINE FOPT

SUBROUTINE PVLS
END SUBROUTINE PVLS
