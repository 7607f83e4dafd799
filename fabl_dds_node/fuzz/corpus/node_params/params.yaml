/**:
  ros__parameters:
    model: model.yaml
    window_frames: 45
    min_score: 0.3
    processing_thread: worker
    qos:
      skeletons: {reliability: best_effort, durability: volatile, depth: 5}
    qos_overrides:
      /fabl/skeletons:
        subscription: {reliability: reliable, history: keep_last, depth: 20}
