# GitHub Classroom autograding for the raster assignment (issue 5). Put this .github folder at
# the top of the assignment's template repository: a copy of pipetrace in which each student
# writes lessons/assignments/raster/raster.cpp, started from starter.cpp beside it. Each push is
# built and graded against the reference by lessons/assignments/classroom/grade.sh; each part of
# the rubric (lessons/assignments/raster/README.md) is one test with its points, and the full
# report (the first divergence of every scene) is in the "Build and grade" step's log and in the
# grade-report artifact.
name: Autograding
"on":
  - push
  - repository_dispatch
  - workflow_dispatch
permissions:
  checks: write
  actions: read
  contents: read
jobs:
  autograding:
    runs-on: ubuntu-24.04
    timeout-minutes: 30
    if: github.actor != 'github-classroom[bot]'
    steps:
      - uses: actions/checkout@v4
      - name: Install what pipetrace needs
        run: |
          sudo apt-get update -qq
          sudo apt-get install -y -qq --no-install-recommends cmake g++ make pkg-config libglm-dev \
            nlohmann-json3-dev libopenimageio-dev doctest-dev libcli11-dev libtinyobjloader-dev \
            libcpp-httplib-dev nodejs
      - name: Build and grade
        run: lessons/assignments/classroom/grade.sh run
        continue-on-error: true
      - name: Keep the report
        uses: actions/upload-artifact@v4
        with:
          name: grade-report
          path: build-classroom/classroom-grade/
          if-no-files-found: warn
      - name: raster.coverage
        id: coverage
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: "E16, E17: the pixels of every span"
          command: lessons/assignments/classroom/grade.sh part raster.coverage
          timeout: 1
          max-score: 6
      - name: raster.edges
        id: edges
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: "E16: xstart and xend of every span"
          command: lessons/assignments/classroom/grade.sh part raster.edges
          timeout: 1
          max-score: 2
      - name: raster.depth
        id: depth
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: "E18: the depth at both ends of every span"
          command: lessons/assignments/classroom/grade.sh part raster.depth
          timeout: 1
          max-score: 1
      - name: raster.attributes
        id: attributes
        uses: classroom-resources/autograding-command-grader@v1
        with:
          test-name: "E20: the attributes at both ends of every span"
          command: lessons/assignments/classroom/grade.sh part raster.attributes
          timeout: 1
          max-score: 1
      - name: Autograding Reporter
        uses: classroom-resources/autograding-grading-reporter@v1
        env:
          COVERAGE_RESULTS: "${{steps.coverage.outputs.result}}"
          EDGES_RESULTS: "${{steps.edges.outputs.result}}"
          DEPTH_RESULTS: "${{steps.depth.outputs.result}}"
          ATTRIBUTES_RESULTS: "${{steps.attributes.outputs.result}}"
        with:
          runners: coverage,edges,depth,attributes
