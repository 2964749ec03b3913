# Replaced by the generator's build (robots/urdf2cpp.py).
