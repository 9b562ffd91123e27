# The hardware boundary: hal/include declares, one backend per platform defines.
