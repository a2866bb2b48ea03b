from heavecomp.cli import main

main()
