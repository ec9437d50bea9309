!----------------------------------------------------------------------
! AUTO-07p equations file for the cross-check of bifctl (tests/auto07p):
! Lorenz's 1984 model of the Hadley circulation (Lorenz-84), written by
! hand from models/lorenz84.toml:
!   x' = -y^2 - z^2 - a*x + a*F
!   y' = x*y - b*x*z - y + G
!   z' = b*x*y + x*z - z
! with a = 1/4, b = 4. PAR(1..4) = F, G, a, b; the Jacobian and the
! parameter derivatives are analytic (JAC = 1 in c.lorenz84). In (F, G) its
! fold and Hopf curves meet at a zero-Hopf point (x = 1 + a/2), and the
! fold curve has a cusp (run_auto_twoparam.py lorenz84 --second G).
!----------------------------------------------------------------------
SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)
  DOUBLE PRECISION :: X, Y, Z, A, B

  X = U(1)
  Y = U(2)
  Z = U(3)
  A = PAR(3)
  B = PAR(4)
  F(1) = -Y**2 - Z**2 - A*X + A*PAR(1)
  F(2) = X*Y - B*X*Z - Y + PAR(2)
  F(3) = B*X*Y + X*Z - Z
  IF (IJAC == 0) RETURN

  DFDU(1, 1) = -A
  DFDU(1, 2) = -2*Y
  DFDU(1, 3) = -2*Z
  DFDU(2, 1) = Y - B*Z
  DFDU(2, 2) = X - 1
  DFDU(2, 3) = -B*X
  DFDU(3, 1) = B*Y + Z
  DFDU(3, 2) = B*X
  DFDU(3, 3) = X - 1
  IF (IJAC == 1) RETURN

  DFDP(1, 1) = A
  DFDP(2, 1) = 0
  DFDP(3, 1) = 0
  DFDP(1, 2) = 0
  DFDP(2, 2) = 1
  DFDP(3, 2) = 0
  DFDP(1, 3) = PAR(1) - X
  DFDP(2, 3) = 0
  DFDP(3, 3) = 0
  DFDP(1, 4) = 0
  DFDP(2, 4) = -X*Z
  DFDP(3, 4) = X*Y
END SUBROUTINE FUNC

! The equilibrium with x = 0 at G = 1/2: y = G, z = 0, F = G^2/a = 1.
SUBROUTINE STPNT(NDIM, U, PAR, T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T

  PAR(1) = 1.0D0
  PAR(2) = 0.5D0
  PAR(3) = 0.25D0
  PAR(4) = 4.0D0
  U(1) = 0.0D0
  U(2) = 0.5D0
  U(3) = 0.0D0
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
