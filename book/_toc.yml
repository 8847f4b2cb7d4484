# Reading order of the website: the chapter's sections, one notebook each.
format: jb-book
root: book/intro
parts:
  - caption: Start here
    chapters:
      - file: notebooks/00-index
  - caption: Electrical systems
    chapters:
      - file: notebooks/01-first-order-circuits
      - file: notebooks/02-series-rlc
      - file: notebooks/03-op-amp-circuits
  - caption: Mechanical systems
    chapters:
      - file: notebooks/04-mass-spring-damper
      - file: notebooks/05-rotational-systems
      - file: notebooks/06-pendulum-linearization
      - file: notebooks/07-gears-and-levers
  - caption: Electromechanical systems
    chapters:
      - file: notebooks/08-dc-motors
      - file: notebooks/09-modeling-procedure
  - caption: Other domains and analogies
    chapters:
      - file: notebooks/10-fluid-thermal
      - file: notebooks/11-analogous-systems
  - caption: Check yourself
    chapters:
      - file: notebooks/12-self-check
      - file: book/running
