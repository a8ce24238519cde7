# Launcher, monitor and configs live here; nothing to build yet.
