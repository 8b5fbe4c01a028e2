"""The physics of the paper: the law, the weak forms, the cohesive law, J*, the asymptotic fields and the
closed-form limits."""
