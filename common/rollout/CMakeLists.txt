# The chunk contract between actors and the learner: RolloutBatch (the rows both sides fill or
# read), the RolloutChunk message <-> batch row conversion, and CheckChunk.
target_sources(qs_common PRIVATE rollout_batch.cpp rollout_chunk.cpp obs_codec.cpp)
