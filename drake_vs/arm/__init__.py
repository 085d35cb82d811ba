"""An eye-in-hand arm: the camera on the flange of a serial arm (a PUMA 560 by default),
the setting of the paper's motivation (Kyrki et al. 2004, Secs. I and VII: joint limits)."""
