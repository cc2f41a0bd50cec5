// Composed into integrate when the scene has no obstacles: nothing to push off or guard.

fn obstacle_contact(x: vec3<f32>) -> vec3<f32> {
    return vec3<f32>(0.0);
}

fn obstacle_guard(x: ptr<function, vec3<f32>>, v: ptr<function, vec3<f32>>) -> bool {
    return false;
}
