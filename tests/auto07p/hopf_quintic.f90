!----------------------------------------------------------------------
! AUTO-07p equations file for the periodic-orbit cross-check of bifctl
! (tests/auto07p_cycles_test.cpp): the subcritical Hopf normal form with a
! quintic term of models/hopf_quintic.toml, written by hand:
!   x' = g x - omega y,  y' = omega x + g y,  g = mu + rho2 - rho2^2,
!   rho2 = x^2 + y^2.
! PAR(1) = mu, PAR(2) = omega; analytic Jacobian.
!----------------------------------------------------------------------
SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)
  DOUBLE PRECISION :: X, Y, R2, G, GX, GY

  X = U(1)
  Y = U(2)
  R2 = X*X + Y*Y
  G = PAR(1) + R2 - R2*R2
  F(1) = G*X - PAR(2)*Y
  F(2) = PAR(2)*X + G*Y
  IF (IJAC == 0) RETURN

  GX = (2 - 4*R2)*X
  GY = (2 - 4*R2)*Y
  DFDU(1, 1) = G + GX*X
  DFDU(1, 2) = GY*X - PAR(2)
  DFDU(2, 1) = PAR(2) + GX*Y
  DFDU(2, 2) = G + GY*Y
  IF (IJAC == 1) RETURN

  DFDP(1, 1) = X
  DFDP(2, 1) = Y
  DFDP(1, 2) = -Y
  DFDP(2, 2) = X
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM, U, PAR, T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T

  PAR(1) = 0.1D0
  PAR(2) = 1.0D0
  U = 0.0D0
END SUBROUTINE STPNT

SUBROUTINE BCND
END SUBROUTINE BCND

SUBROUTINE ICND
END SUBROUTINE ICND

SUBROUTINE FOPT
END SUBROUTINE FOPT

SUBROUTINE PVLS
END SUBROUTINE PVLS
