# two_short.yaml as another system on the same DDS domain and host: its topics have another
# prefix, so neither system hears the other.
extends: two_short.yaml
name: two_short_other
transport:
  system: other
