"""Pictures: the fields near the tip and the paper's figures."""
