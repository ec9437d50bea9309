!----------------------------------------------------------------------
! AUTO-07p equations file for the cross-check of bifctl (tests/auto07p):
! the classic AUTO demo `ab`, an exothermic first-order reaction A -> B in
! a continuously stirred tank reactor. The same model for bifctl is
! models/ab.toml:
!   u1' = -u1 + p1*(1 - u1)*exp(u2)
!   u2' = -u2 + p1*p2*(1 - u1)*exp(u2) - p3*u2
! with p2 = 14, p3 = 2, continued in p1 from the trivial state at p1 = 0.
! PAR(1..3) = p1, p2, p3; the Jacobian is analytic (JAC = 1 in c.ab).
!----------------------------------------------------------------------
SUBROUTINE FUNC(NDIM, U, ICP, PAR, IJAC, F, DFDU, DFDP)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM, ICP(*), IJAC
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(OUT) :: F(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: DFDU(NDIM, NDIM), DFDP(NDIM, *)
  DOUBLE PRECISION :: U1, U2, E

  U1 = U(1)
  U2 = U(2)
  E = EXP(U2)
  F(1) = -U1 + PAR(1)*(1 - U1)*E
  F(2) = -U2 + PAR(1)*PAR(2)*(1 - U1)*E - PAR(3)*U2
  IF (IJAC == 0) RETURN

  DFDU(1, 1) = -1 - PAR(1)*E
  DFDU(1, 2) = PAR(1)*(1 - U1)*E
  DFDU(2, 1) = -PAR(1)*PAR(2)*E
  DFDU(2, 2) = -1 + PAR(1)*PAR(2)*(1 - U1)*E - PAR(3)
  IF (IJAC == 1) RETURN

  DFDP(1, 1) = (1 - U1)*E
  DFDP(2, 1) = PAR(2)*(1 - U1)*E
  DFDP(1, 2) = 0
  DFDP(2, 2) = PAR(1)*(1 - U1)*E
  DFDP(1, 3) = 0
  DFDP(2, 3) = -U2
END SUBROUTINE FUNC

SUBROUTINE STPNT(NDIM, U, PAR, T)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(INOUT) :: U(NDIM), PAR(*)
  DOUBLE PRECISION, INTENT(IN) :: T

  PAR(1) = 0.0D0
  PAR(2) = 14.0D0
  PAR(3) = 2.0D0
  U(1) = 0.0D0
  U(2) = 0.0D0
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
