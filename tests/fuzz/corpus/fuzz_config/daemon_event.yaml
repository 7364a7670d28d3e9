loop:
  trigger: event
  period_s: 0.1
dds:
  domain_id: 17
  topic_prefix: fleet
