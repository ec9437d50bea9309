!----------------------------------------------------------------------
! AUTO-07p equations file for the periodic-orbit cross-check of bifctl
! (tests/auto07p_cycles_test.cpp): the Roessler system of
! models/rossler.toml, written by hand:
!   x' = -y - z,  y' = x + a y,  z' = b + z (x - c),
! PAR(1) = a, PAR(2) = b = 2, PAR(3) = c = 4; analytic Jacobian. STPNT is
! the equilibrium near the origin at a = 0.13.
!----------------------------------------------------------------------
SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)

  F(1) = -U(2) - U(3)
  F(2) = U(1) + PAR(1)*U(2)
  F(3) = PAR(2) + U(3)*(U(1) - PAR(3))
  IF (IJAC == 0) RETURN

  DFDU(1, 1) = 0
  DFDU(1, 2) = -1
  DFDU(1, 3) = -1
  DFDU(2, 1) = 1
  DFDU(2, 2) = PAR(1)
  DFDU(2, 3) = 0
  DFDU(3, 1) = U(3)
  DFDU(3, 2) = 0
  DFDU(3, 3) = U(1) - PAR(3)
  IF (IJAC == 1) RETURN

  DFDP(1, 1) = 0
  DFDP(2, 1) = U(2)
  DFDP(3, 1) = 0
  DFDP(1, 2) = 0
  DFDP(2, 2) = 0
  DFDP(3, 2) = 1
  DFDP(1, 3) = 0
  DFDP(2, 3) = 0
  DFDP(3, 3) = -U(3)
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM, U, PAR, T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T
  DOUBLE PRECISION :: Z

  PAR(1) = 0.13D0
  PAR(2) = 2.0D0
  PAR(3) = 4.0D0
  ! z = (c - sqrt(c^2 - 4 a b)) / (2 a), x = a z, y = -z
  Z = (PAR(3) - SQRT(PAR(3)**2 - 4*PAR(1)*PAR(2)))/(2*PAR(1))
  U(1) = PAR(1)*Z
  U(2) = -Z
  U(3) = Z
END SUBROUTINE STPNT

SUBROUTINE BCND
END SUBROUTINE BCND

SUBROUTINE ICND
END SUBROUTINE ICND

SUBROUTINE FOPT
END SUBROUTINE FOPT

SUBROUTINE PVLS
END SUBROUTINE PVLS
