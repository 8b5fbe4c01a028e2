"""What is read from a solution: crack-tip parameters and convergence studies."""
