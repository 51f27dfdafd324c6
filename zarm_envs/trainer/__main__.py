from zarm_envs.trainer.cli import main

main()
