!----------------------------------------------------------------------
! AUTO-07p equations file for the cross-check of bifctl (tests/auto07p):
! the classic AUTO demo `ab`, an exothermic first-order reaction A -> B in
! a continuously stirred tank reactor. The same model for bifctl is
! models/ab.toml:
!   u1' = -u1 + p1*(1 - u1)*exp(u2)
!   u2' = -u2 + p1*p2*(1 - u1)*exp(u2) - p3*u2
! with p2 = 14, p3 = 2, continued in p1 from the trivial state at p1 = 0.
! PAR(1..3) = p1, p2, p3; the Jacobian is analytic (JAC = 1 in c.ab). PVLS
! puts the first Lyapunov coefficient in PAR(4) (for run_auto_twoparam.py).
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

! PAR(4) = l1, the first Lyapunov coefficient of the equilibrium U at PAR
! where its Jacobian has a complex pair lambda = tr/2 + i omega (else 0),
! from the derivatives of FUNC written out by hand: with E = PAR(1) exp(U2),
!   B(x, y)    = E ((1 - U1) x2 y2 - x1 y2 - x2 y1) (1, PAR(2)),
!   C(x, y, z) = E ((1 - U1) x2 y2 z2 - x1 y2 z2 - y1 x2 z2 - z1 x2 y2) (1, PAR(2)),
! and Kuznetsov's formula (Elements of Applied Bifurcation Theory, 3rd ed.,
! (3.20)) with A q = lambda q, |q| = 1, conj(p)^T A = lambda conj(p)^T,
! conj(p)^T q = 1:
!   l1 = Re[<p, C(q, q, qb)> - 2 <p, B(q, A^-1 B(q, qb))>
!           + <p, B(qb, (2 i omega - A)^-1 B(q, q))>] / (2 omega).
! AUTO's own GH test function is this coefficient by finite differences
! (FNGHEQ, steps of about 6e-6); run_auto_twoparam.py monitors PAR(4) on
! Hopf curves (and locates its zero with UZR) to tell how far AUTO's GH
! is from the zero of the exact coefficient on AUTO's own curve. Not used
! by the continuation itself.
SUBROUTINE PVLS(NDIM, U, PAR)
  IMPLICIT NONE
  INTEGER, INTENT(IN) :: NDIM
  DOUBLE PRECISION, INTENT(IN) :: U(NDIM)
  DOUBLE PRECISION, INTENT(INOUT) :: PAR(*)
  DOUBLE PRECISION :: E, A(2, 2), TR, DET, DISC, OMEGA, NRM
  COMPLEX(KIND(1.0D0)) :: LAMBDA, Q(2), QB(2), R(2), RQ, H11(2), H20(2), M(2, 2), S(2)
  COMPLEX(KIND(1.0D0)), PARAMETER :: I = (0.0D0, 1.0D0)

  E = PAR(1)*EXP(U(2))
  A(1, 1) = -1 - E
  A(1, 2) = E*(1 - U(1))
  A(2, 1) = -PAR(2)*E
  A(2, 2) = -1 + PAR(2)*E*(1 - U(1)) - PAR(3)
  TR = A(1, 1) + A(2, 2)
  DET = A(1, 1)*A(2, 2) - A(1, 2)*A(2, 1)
  DISC = DET - TR*TR/4
  PAR(4) = 0
  IF (DISC <= 0 .OR. A(1, 2) == 0) RETURN
  OMEGA = SQRT(DISC)
  LAMBDA = TR/2 + I*OMEGA
  Q(1) = A(1, 2)
  Q(2) = LAMBDA - A(1, 1)
  NRM = SQRT(ABS(Q(1))**2 + ABS(Q(2))**2)
  Q = Q/NRM
  QB = CONJG(Q)
  R(1) = A(2, 1)
  R(2) = LAMBDA - A(1, 1)
  RQ = R(1)*Q(1) + R(2)*Q(2)
  ! h11 = A^-1 B(q, qb), h20 = (2 i omega - A)^-1 B(q, q)
  M = A
  H11 = SOLVE(M, BF(Q, QB))
  M = -A
  M(1, 1) = M(1, 1) + 2*I*OMEGA
  M(2, 2) = M(2, 2) + 2*I*OMEGA
  H20 = SOLVE(M, BF(Q, Q))
  S = CF(Q, Q, QB) - 2*BF(Q, H11) + BF(QB, H20)
  PAR(4) = DBLE((R(1)*S(1) + R(2)*S(2))/RQ)/(2*OMEGA)

CONTAINS

  FUNCTION BF(X, Y)
    COMPLEX(KIND(1.0D0)), INTENT(IN) :: X(2), Y(2)
    COMPLEX(KIND(1.0D0)) :: BF(2)
    BF(1) = E*((1 - U(1))*X(2)*Y(2) - X(1)*Y(2) - X(2)*Y(1))
    BF(2) = PAR(2)*BF(1)
  END FUNCTION BF

  FUNCTION CF(X, Y, Z)
    COMPLEX(KIND(1.0D0)), INTENT(IN) :: X(2), Y(2), Z(2)
    COMPLEX(KIND(1.0D0)) :: CF(2)
    CF(1) = E*((1 - U(1))*X(2)*Y(2)*Z(2) - X(1)*Y(2)*Z(2) - Y(1)*X(2)*Z(2) - Z(1)*X(2)*Y(2))
    CF(2) = PAR(2)*CF(1)
  END FUNCTION CF

  ! The solution of the 2 x 2 system MM x = B by Cramer's rule.
  FUNCTION SOLVE(MM, B)
    COMPLEX(KIND(1.0D0)), INTENT(IN) :: MM(2, 2), B(2)
    COMPLEX(KIND(1.0D0)) :: SOLVE(2), D
    D = MM(1, 1)*MM(2, 2) - MM(1, 2)*MM(2, 1)
    SOLVE(1) = (B(1)*MM(2, 2) - MM(1, 2)*B(2))/D
    SOLVE(2) = (MM(1, 1)*B(2) - MM(2, 1)*B(1))/D
  END FUNCTION SOLVE
END SUBROUTINE PVLS
