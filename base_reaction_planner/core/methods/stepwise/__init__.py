"""The report's step-by-step schemes (§6.4): ``report`` as printed and the velocity-continuous ``local``."""
