"""What is solved and how it is discretised, per model: the dimensionless, validated inputs.

:mod:`~ngcrack.inputs.strip` (:class:`StripProblem`, the vocabulary of conditions, faces and
zones), :mod:`~ngcrack.inputs.discretization` (:class:`Discretization`), the tolerance table's
engine :mod:`~ngcrack.inputs.tolerance`, the crack-tip model's :mod:`~ngcrack.inputs.tip` and the
sheet's :mod:`~ngcrack.inputs.sheet`.  Plain dataclasses: nothing here imports NGSolve, so a
problem is built and checked without the finite-element machinery.
"""
