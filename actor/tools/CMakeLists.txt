# qs-render and other actor-side binaries
