fabl_dds_node:
  ros__parameters: {model: m.yaml, stride: 2, max_persons: 10}
