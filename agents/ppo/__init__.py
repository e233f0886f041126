"""PPO for dmgait, in the shape of an Acme agent: config, networks, learning, acting."""
