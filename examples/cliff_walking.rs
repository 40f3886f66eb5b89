//! `rl` on its own: Sutton & Barto's cliff walking (*Reinforcement Learning: An Introduction*, 2nd ed.,
//! Example 6.6), learned by Q-learning and by SARSA with the textbook's settings.
//!
//! A 4 x 12 grid; the start is the bottom-left cell, the goal the bottom-right one, and the cells between
//! them are a cliff. Every move costs 1, a move into the cliff costs 100 and puts the walker back on the
//! start. Both learners explore epsilon-greedily (epsilon 0.1) with alpha 0.5 and gamma 1. The textbook
//! result: Q-learning's greedy path runs along the cliff edge (13 steps, the optimum), SARSA's keeps away
//! from it, and SARSA earns more per episode while it explores, because it learns the value of the
//! exploring walker, falls included.
//!
//! ```sh
//! cargo run --release --example cliff_walking             # 1000 episodes, seed 1
//! cargo run --release --example cliff_walking -- 500 7    # episodes, seed
//! ```

use rand::SeedableRng;
use rand::rngs::Xoshiro256PlusPlus;
use rl::{
    Activation, Algorithm, CliffWalking, Exploration, GridStep, Learner, LearnerConfig, QTable,
    Schedule, Traces, Transition,
};

type Cliff = CliffWalking;
const ROWS: usize = Cliff::ROWS;
const COLS: usize = Cliff::COLS;
const STATES: usize = Cliff::STATES;
/// Up, right, down, left: the order of the Q-table's columns.
const ACTIONS: usize = Cliff::ACTIONS;
const ARROWS: [char; ACTIONS] = ['^', '>', 'v', '<'];
/// Cells are numbered row-major from the top-left corner.
const START: usize = Cliff::START;
const GOAL: usize = Cliff::GOAL;
/// Online returns are averaged over this many final episodes.
const LAST: usize = 100;

/// The online return of every episode, the falls of the last `LAST` episodes, and the mean table of the
/// second half of training.
struct Run {
    returns: Vec<f64>,
    late_falls: usize,
    mean_table: QTable,
}

fn train(algorithm: Algorithm, episodes: usize, seed: u64) -> Result<Run, rl::RlError> {
    let mut learner = Learner::new(LearnerConfig {
        states: STATES,
        actions: ACTIONS,
        algorithm,
        exploration: Exploration::EpsilonGreedy {
            epsilon: Schedule::constant(0.1),
        },
        alpha: Schedule::constant(0.5),
        gamma: Schedule::constant(1.0),
        // 0 is above every true value (all are negative), so untried moves look attractive: the
        // optimism itself makes the walker try everything early on.
        initial_q: 0.0,
        traces: Traces::None,
        seed,
    })?;
    // The learner owns no randomness for these algorithms: every exploratory draw comes from this
    // seeded stream, so a run is repeatable bit for bit.
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut returns = Vec::with_capacity(episodes);
    let mut late_falls = 0;
    let mut sum = vec![0.0; STATES * ACTIONS];
    for episode in 0..episodes {
        let mut state = START;
        let mut action = learner.act(&Activation::crisp(state), &mut rng)?;
        loop {
            let x = Activation::crisp(state);
            // Falling is not the end of an episode: the walker pays and starts again, so an episode
            // only ends at the goal.
            let GridStep {
                next,
                reward,
                terminal: done,
            } = Cliff::step(state, action.dominant(&x, ACTIONS)?)?;
            if reward < -1.0 && episode + LAST >= episodes {
                late_falls += 1;
            }
            let x_next = Activation::crisp(next);
            let mut transition = Transition::new(x, action, reward, x_next.clone(), done);
            // The next action is chosen before learning because SARSA's target is the value of the
            // action really taken next, exploration included; Q-learning ignores it and bootstraps on
            // the best action instead. That one difference is the whole story of this example.
            let next_action = if done {
                None
            } else {
                Some(learner.act(&x_next, &mut rng)?)
            };
            if algorithm == Algorithm::Sarsa
                && let Some(a) = &next_action
            {
                transition = transition.with_next_action(a.clone());
            }
            learner.learn(&transition)?;
            match next_action {
                Some(a) => (state, action) = (next, a),
                None => break,
            }
        }
        learner.end_episode();
        returns.push(learner.stats().last_episode_return);
        if episode >= episodes / 2 {
            for (s, v) in sum.iter_mut().zip(learner.q_table().values()) {
                *s += v;
            }
        }
    }
    // With alpha fixed at 0.5 the table never settles: each update jumps halfway to a target that
    // depends on the next random move, and on SARSA's safe route the moves differ by about one step's
    // cost, so the last table's argmax can point into a wall somewhere. The mean of the tables over the
    // second half of training (Polyak-Ruppert averaging) is what they fluctuate around.
    let count = (episodes - episodes / 2) as f64;
    let mut mean_table = QTable::new(STATES, ACTIONS)?;
    for (i, total) in sum.iter().enumerate() {
        mean_table.set(i / ACTIONS, i % ACTIONS, total / count)?;
    }
    Ok(Run {
        returns,
        late_falls,
        mean_table,
    })
}

/// The cells and moves of the greedy walk from the start; `None` if it falls or goes round in circles.
fn greedy_path(table: &QTable) -> Result<Option<Vec<(usize, usize)>>, rl::RlError> {
    let mut path = Vec::new();
    let mut state = START;
    while path.len() < STATES {
        let action = table.greedy(state)?;
        path.push((state, action));
        let GridStep {
            next,
            reward,
            terminal: done,
        } = Cliff::step(state, action)?;
        if reward < -1.0 {
            return Ok(None);
        }
        if done {
            return Ok(Some(path));
        }
        state = next;
    }
    Ok(None)
}

fn draw(path: &[(usize, usize)]) {
    for row in 0..ROWS {
        let line: String = (0..COLS)
            .map(|col| {
                let cell = row * COLS + col;
                let on_path = path.iter().find(|&&(s, _)| s == cell);
                match (cell, on_path) {
                    (START, _) => 'S',
                    (GOAL, _) => 'G',
                    (_, Some(&(_, a))) => ARROWS[a],
                    _ if Cliff::is_cliff(cell) => '#',
                    _ => '.',
                }
            })
            .flat_map(|c| [' ', c])
            .collect();
        println!("   {line}");
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1);
    let episodes: usize = args.next().map_or(Ok(1000), |s| s.parse())?;
    let seed: u64 = args.next().map_or(Ok(1), |s| s.parse())?;
    if episodes < LAST {
        return Err(format!("need at least {LAST} episodes").into());
    }
    println!(
        "cliff walking, 4 x 12: epsilon 0.1, alpha 0.5, gamma 1, {episodes} episodes, seed {seed}"
    );
    println!("(S start, G goal, # cliff; the greedy path's first move from S is up)\n");
    for (name, algorithm) in [
        ("Q-learning", Algorithm::QLearning),
        ("SARSA", Algorithm::Sarsa),
    ] {
        let run = train(algorithm, episodes, seed)?;
        let late = &run.returns[episodes - LAST..];
        let mean = late.iter().sum::<f64>() / LAST as f64;
        println!(
            "{name}: online return {mean:.1} per episode over the last {LAST} (exploring), \
             {} falls",
            run.late_falls
        );
        match greedy_path(&run.mean_table)? {
            Some(path) => {
                println!("  greedy path: {} steps", path.len());
                draw(&path);
            }
            None => println!("  greedy path: does not reach the goal (train longer)"),
        }
        println!();
    }
    Ok(())
}
