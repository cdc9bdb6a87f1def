"""The glenoid cap under a rigid head held at a prescribed centre: the load the head needs
there and its exact derivative in the centre's position.

This is the displacement-controlled twin of ``loaded_head``: with the head centre d fixed,
the cartilage is solved alone, and the load P(d) that holds the head (the head-centre rows
of the residual: the pull on the head, which is the load on the glenoid) and the stiffness
dP/dd follow from the converged state. The stiffness is the cartilage's tangent condensed
on the head's three unknowns,

    dP/dd = K_hh - K_hf K_ff^-1 K_fh,

with the exact tangent of the frictionless contact and the neo-Hookean continuum (``fe``),
so a recruitment can hold the joint force to what the deformed cap carries, with a Newton
(not finite-difference) derivative. Units: mm and N, the cap's frame (``cap_geometry``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fe.solver import NewtonOptions
from .loaded_head import HOLD_MAX_ITER, HeadLoad, LoadedHead


@dataclass
class CapLinearisation:
    """The cap at a state with the head centre held, linearised in the centre.

    With the cartilage's residual r_f and the tangent's blocks at the state, a move of the
    centre by dd moves the cartilage by du_f = -K_ff^-1 (r_f + K_fh dd) (one Newton step of
    the held cartilage), and the load that holds the head becomes P0 + S dd, with
    P0 = f_h - K_hf K_ff^-1 r_f (f_h the head rows of the internal force) and
    S = K_hh - K_hf K_ff^-1 K_fh. At a converged state r_f = 0: P0 is the load and S its
    exact derivative dP/dd.

    Parameters
    ----------
    u : numpy.ndarray
        The state, all unknowns.
    centre : numpy.ndarray, shape (3,)
        The head centre there (mm, the cap's frame).
    load : numpy.ndarray, shape (3,)
        P0, the pull on the head that holds it (N): the load on the glenoid.
    stiffness : numpy.ndarray, shape (3, 3)
        S, in N/mm.
    free_residual_N : float
        max |r_f|, the cartilage's out-of-balance force (N); inf where K_ff is singular there.
    correction : numpy.ndarray, shape (nf,)
        K_ff^-1 r_f (mm).
    sensitivity : numpy.ndarray, shape (nf, 3)
        K_ff^-1 K_fh.
    free : numpy.ndarray of int
        The cartilage's unknowns (the state's entries ``correction`` applies to).
    head : numpy.ndarray of int
        The head centre's unknowns.
    """

    u: np.ndarray
    centre: np.ndarray
    load: np.ndarray
    stiffness: np.ndarray
    free_residual_N: float
    correction: np.ndarray
    sensitivity: np.ndarray
    free: np.ndarray
    head: np.ndarray

    def state_at(self, centre) -> np.ndarray:
        """The state one Newton step gives with the centre moved to ``centre``.

        Parameters
        ----------
        centre : array_like, shape (3,)
            The new centre (mm).

        Returns
        -------
        numpy.ndarray
            All unknowns.
        """
        c = np.asarray(centre, dtype=float)
        u = self.u.copy()
        u[self.head] = c
        u[self.free] -= self.correction + self.sensitivity @ (c - self.centre)
        return u

    def load_at(self, centre) -> np.ndarray:
        """P0 + S (centre - this centre): the load to first order.

        Parameters
        ----------
        centre : array_like, shape (3,)
            A centre (mm).

        Returns
        -------
        numpy.ndarray, shape (3,)
            The load (N).
        """
        return self.load + self.stiffness @ (np.asarray(centre, dtype=float) - self.centre)


@dataclass
class HeldState:
    """The cap with the head centre held, solved by Newton.

    Parameters
    ----------
    success : bool
        Whether the cartilage converged with the head there.
    message : str
        Newton's words, or why the state is not acceptable (the head out of contact).
    centre : numpy.ndarray, shape (3,)
        The head centre asked for (mm, the cap's frame).
    linearisation : CapLinearisation or None
        The converged state, its load and stiffness (None on failure).
    nit : int
        Newton iterations spent.
    """

    success: bool
    message: str
    centre: np.ndarray
    linearisation: CapLinearisation | None
    nit: int


class HeldHead:
    """The cap of a ``LoadedHead`` with its head centre prescribed.

    Parameters
    ----------
    model : LoadedHead
        The cap, its material and its head (any loads: the head's rows are held, so the
        load on them never enters the cartilage's equations).
    atol_N : float, optional
        The Newton tolerance on the cartilage's residual, in N (default the model's).
    """

    def __init__(self, model: LoadedHead, atol_N: float | None = None):
        self.model = model
        self.head = np.asarray(model.head_dofs, dtype=np.int64)
        self.system = model.held_system
        self.free = self.system.free
        self.atol = model.solver.atol if atol_N is None else float(atol_N)
        self.options = NewtonOptions(atol=self.atol, max_iter=HOLD_MAX_ITER)

    def step(self, label: float = 0.0) -> HeadLoad:
        """The step of a held solve: no load on the centre (its rows are held).

        Parameters
        ----------
        label : float, optional
            The time, in s (default 0).

        Returns
        -------
        HeadLoad
            A step without load.
        """
        return HeadLoad(float(label), np.zeros(3))

    def solve(self, centre, guess=None, label: float = 0.0) -> HeldState:
        """The cartilage with the head centre at ``centre``, from the state ``guess``.

        A move Newton cannot make at once is made in halves (``LoadedHead.hold``).

        Parameters
        ----------
        centre : array_like, shape (3,)
            The head centre (mm, the cap's frame).
        guess : numpy.ndarray, optional
            A state near it (default: the rest state).
        label : float, optional
            The time, in s, of the step the parts see (default 0).

        Returns
        -------
        HeldState
            The converged state linearised there; ``success`` False with the reason where
            the cartilage has no solution there or the head is out of contact.
        """
        target = np.asarray(centre, dtype=float)
        u0 = self.model.rest() if guess is None else np.asarray(guess, dtype=float)
        u, nit, why = self.model.hold(target, u0, label, self.options)
        if why is None and u is not None:
            why = self.model.check(u, label)
        if why is not None or u is None:
            return HeldState(False, why or "no state", target, None, nit)
        return HeldState(True, "converged", target, self.linearise(u, label), nit)

    def linearise(self, u, label: float = 0.0) -> CapLinearisation:
        """The cap at a state (converged or not), linearised in the head centre: one
        assembly and one factorisation of K_ff with four right-hand sides.

        Parameters
        ----------
        u : numpy.ndarray
            The state, all unknowns.
        label : float, optional
            The time, in s (default 0).

        Returns
        -------
        CapLinearisation
            P0, S, the cartilage's residual and the Newton step's terms.
        """
        u = np.asarray(u, dtype=float)
        r, k = self.model.system.assemble(u, self.step(label))
        k = k.tocsr()
        rows_f, rows_h = k[self.free], k[self.head]
        k_ff = rows_f[:, self.free].tocsr()
        rhs = np.column_stack([r[self.free], rows_f[:, self.head].toarray()])
        sol = np.asarray(self.system.solver.solve(k_ff, rhs)).reshape(len(self.free), 4)
        k_hf, k_hh = rows_h[:, self.free], rows_h[:, self.head].toarray()
        load = r[self.head] - k_hf @ sol[:, 0]
        out_of_balance = float(np.max(np.abs(r[self.free]), initial=0.0)) if np.all(np.isfinite(sol)) else np.inf
        return CapLinearisation(u, u[self.head].copy(), load, k_hh - k_hf @ sol[:, 1:], out_of_balance, sol[:, 0],
                                sol[:, 1:], self.free, self.head)
