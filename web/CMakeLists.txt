# The web viewer's tests (Node, Playwright driving Debian's chromium), registered with CTest.
